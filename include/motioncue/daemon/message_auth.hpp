#pragma once
/// \file
/// Shared-key authentication of the messages the daemon obeys (engine_command_t) and cues
/// from (vehicle_state_t): HMAC-SHA256 (OpenSSL's libcrypto) with a key both sides read from
/// a key file. The tag is the message's last field, `auth_tag[32]`; it covers the channel
/// name, one NUL byte and the message's LCM encoding up to the tag (fingerprint, session_id,
/// seq and every other field), so it is computed on the encoded bytes before anything is
/// decoded. Comparison is constant-time (CRYPTO_memcmp). docs/daemon.md, Security.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace motioncue {

constexpr std::size_t kAuthTagBytes = 32;

class MessageAuth {
 public:
  /// Authentication off: enabled() is false; verify() accepts everything, sign() writes zeros.
  MessageAuth() = default;
  /// With `key` (raw bytes, 32 to 64; empty: off). Throws std::runtime_error if libcrypto fails.
  explicit MessageAuth(const std::string& key);
  ~MessageAuth();
  MessageAuth(const MessageAuth&) = delete;
  MessageAuth& operator=(const MessageAuth&) = delete;

  bool enabled() const noexcept { return ctx_ != nullptr; }
  /// Writes the tag of the encoded message `data` (`size` bytes, its last 32 the tag field)
  /// into those last 32 bytes. One thread per object.
  void sign(const char* channel, std::uint8_t* data, std::size_t size) noexcept;
  /// True when the tag in the last 32 bytes of `data` is right (always when disabled).
  bool verify(const char* channel, const std::uint8_t* data, std::size_t size) noexcept;

 private:
  bool mac(const char* channel, const std::uint8_t* data, std::size_t size, std::uint8_t out[kAuthTagBytes]) noexcept;
  void* mac_ = nullptr;  // EVP_MAC*
  void* ctx_ = nullptr;  // EVP_MAC_CTX*
};

/// Reads a key file: the key as 64 to 128 hexadecimal digits (whitespace and lines starting
/// with '#' ignored). The file must be a regular file owned by the effective user or root and
/// neither group- nor world-accessible (chmod 600). Throws std::runtime_error saying what is
/// wrong and how to fix it.
std::string read_auth_key_file(const std::filesystem::path& file);

}  // namespace motioncue
