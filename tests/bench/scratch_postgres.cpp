// A throwaway PostgreSQL server for the benchmark scripts (tests/support/postgres_server.h, as
// the tests start theirs): prints the URI of a fresh database, serves until SIGINT or SIGTERM,
// then stops and removes it.
//
//   build/bin/scratch_postgres [DATABASE]   ->   postgresql://seek@127.0.0.1:PORT/DATABASE

#include <signal.h>

#include <cstdio>
#include <exception>

#include "tests/support/postgres_server.h"

int main(int argc, char** argv) {
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  try {
    seek::testing::PostgresServer server("scratch_postgres");
    std::printf("%s\n", server.create_database(argc > 1 ? argv[1] : "seek").c_str());
    std::fflush(stdout);
    int signal = 0;
    sigwait(&stop, &signal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scratch_postgres: %s\n", e.what());
    return 1;
  }
}
