#include "motioncue/daemon/message_auth.hpp"

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/params.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace motioncue {

MessageAuth::MessageAuth(const std::string& key) {
  if (key.empty()) return;
  EVP_MAC* mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  EVP_MAC_CTX* ctx = mac ? EVP_MAC_CTX_new(mac) : nullptr;
  char digest[] = "SHA256";
  OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0), OSSL_PARAM_construct_end()};
  if (!ctx || EVP_MAC_init(ctx, reinterpret_cast<const unsigned char*>(key.data()), key.size(), params) != 1) {
    EVP_MAC_CTX_free(ctx);
    EVP_MAC_free(mac);
    throw std::runtime_error("libcrypto: cannot set up HMAC-SHA256");
  }
  mac_ = mac;
  ctx_ = ctx;
}

MessageAuth::~MessageAuth() {
  EVP_MAC_CTX_free(static_cast<EVP_MAC_CTX*>(ctx_));
  EVP_MAC_free(static_cast<EVP_MAC*>(mac_));
}

bool MessageAuth::mac(const char* channel, const std::uint8_t* data, std::size_t size,
                      std::uint8_t out[kAuthTagBytes]) noexcept {
  auto* ctx = static_cast<EVP_MAC_CTX*>(ctx_);
  if (size < kAuthTagBytes) return false;
  const unsigned char nul = 0;
  std::size_t n = 0;
  // Re-initialised with the key set at construction (no key passed: the same one).
  return EVP_MAC_init(ctx, nullptr, 0, nullptr) == 1 &&
         EVP_MAC_update(ctx, reinterpret_cast<const unsigned char*>(channel), std::strlen(channel)) == 1 &&
         EVP_MAC_update(ctx, &nul, 1) == 1 && EVP_MAC_update(ctx, data, size - kAuthTagBytes) == 1 &&
         EVP_MAC_final(ctx, out, &n, kAuthTagBytes) == 1 && n == kAuthTagBytes;
}

void MessageAuth::sign(const char* channel, std::uint8_t* data, std::size_t size) noexcept {
  if (size < kAuthTagBytes) return;
  std::uint8_t t[kAuthTagBytes] = {};
  if (enabled() && !mac(channel, data, size, t)) std::memset(t, 0, sizeof t);
  std::memcpy(data + size - kAuthTagBytes, t, kAuthTagBytes);
}

bool MessageAuth::verify(const char* channel, const std::uint8_t* data, std::size_t size) noexcept {
  if (!enabled()) return true;
  std::uint8_t t[kAuthTagBytes];
  if (!mac(channel, data, size, t)) return false;
  return CRYPTO_memcmp(t, data + size - kAuthTagBytes, kAuthTagBytes) == 0;
}

std::string read_auth_key_file(const std::filesystem::path& file) {
  struct stat st {};
  if (stat(file.c_str(), &st) != 0) throw std::runtime_error("cannot read the key file " + file.string() + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("the key file " + file.string() + " is not a regular file");
  if (st.st_uid != geteuid() && st.st_uid != 0)
    throw std::runtime_error("the key file " + file.string() + " is owned by uid " + std::to_string(st.st_uid) +
                             "; it must be owned by this user or root");
  if (st.st_mode & 077)
    throw std::runtime_error("the key file " + file.string() + " is accessible by group or others (mode " +
                             [&] { std::ostringstream o; o << std::oct << (st.st_mode & 0777); return o.str(); }() +
                             "); chmod 600 it");
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open the key file " + file.string());
  std::string hex, line;
  while (std::getline(in, line)) {
    std::size_t i = line.find_first_not_of(" \t\r");
    if (i == std::string::npos || line[i] == '#') continue;
    for (char c : line)
      if (!std::isspace(static_cast<unsigned char>(c))) hex += c;
  }
  if (hex.size() % 2 != 0 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    throw std::runtime_error("the key file " + file.string() + " must hold the key as hexadecimal digits (an even number of them)");
  std::string key;
  for (std::size_t i = 0; i < hex.size(); i += 2) key += char(std::stoi(hex.substr(i, 2), nullptr, 16));
  if (key.size() < 32 || key.size() > 64)
    throw std::runtime_error("the key file " + file.string() + " holds " + std::to_string(key.size()) +
                             " bytes; the key must be 32 to 64 bytes (64 to 128 hex digits; e.g. openssl rand -hex 32)");
  return key;
}

}  // namespace motioncue
