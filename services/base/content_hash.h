#pragma once
// Content hashes: the ids of skills and plans. A hash is SHA-256 over a canonical byte stream
// (little-endian integers, IEEE-754 doubles bit for bit, length-prefixed strings), so the same
// content gives the same id on every machine.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace seek {

class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;

  ContentHasher& add(std::string_view text);
  ContentHasher& add(double value);
  ContentHasher& add(std::int64_t value);
  ContentHasher& add(std::uint64_t value);
  ContentHasher& add(std::span<const double> values);
  ContentHasher& add_bytes(std::span<const std::uint8_t> bytes);

  // The first `hex_digits` hex digits of the digest (64 = all of it). Ends the hasher.
  std::string finish(int hex_digits = 16);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Hash of raw bytes, hex.
std::string sha256_hex(std::string_view bytes, int hex_digits = 64);

}  // namespace seek
