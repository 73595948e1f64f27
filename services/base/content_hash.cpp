#include "services/base/content_hash.h"

#include <openssl/evp.h>

#include <bit>
#include <cstring>

#include "services/base/error.h"

namespace seek {

struct ContentHasher::Impl {
  EVP_MD_CTX* context = EVP_MD_CTX_new();
  bool finished = false;
  ~Impl() { EVP_MD_CTX_free(context); }
};

ContentHasher::ContentHasher() : impl_(std::make_unique<Impl>()) {
  SEEK_CHECK(impl_->context != nullptr);
  SEEK_CHECK(EVP_DigestInit_ex(impl_->context, EVP_sha256(), nullptr) == 1);
}

ContentHasher::~ContentHasher() = default;

ContentHasher& ContentHasher::add_bytes(std::span<const std::uint8_t> bytes) {
  SEEK_CHECK(!impl_->finished);
  SEEK_CHECK(EVP_DigestUpdate(impl_->context, bytes.data(), bytes.size()) == 1);
  return *this;
}

ContentHasher& ContentHasher::add(std::uint64_t value) {
  std::uint8_t bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  return add_bytes(bytes);
}

ContentHasher& ContentHasher::add(std::int64_t value) {
  return add(static_cast<std::uint64_t>(value));
}

ContentHasher& ContentHasher::add(double value) {
  // Canonical zero: -0.0 and 0.0 are the same content.
  if (value == 0.0) value = 0.0;
  return add(std::bit_cast<std::uint64_t>(value));
}

ContentHasher& ContentHasher::add(std::string_view text) {
  add(static_cast<std::uint64_t>(text.size()));
  return add_bytes({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

ContentHasher& ContentHasher::add(std::span<const double> values) {
  add(static_cast<std::uint64_t>(values.size()));
  for (double v : values) add(v);
  return *this;
}

std::string ContentHasher::finish(int hex_digits) {
  SEEK_CHECK(!impl_->finished);
  SEEK_CHECK(hex_digits > 0 && hex_digits <= 64);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  SEEK_CHECK(EVP_DigestFinal_ex(impl_->context, digest, &length) == 1);
  impl_->finished = true;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length && static_cast<int>(out.size()) < hex_digits; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 0xF];
  }
  out.resize(static_cast<size_t>(hex_digits));
  return out;
}

std::string sha256_hex(std::string_view bytes, int hex_digits) {
  ContentHasher hasher;
  hasher.add_bytes({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  return hasher.finish(hex_digits);
}

}  // namespace seek
