#pragma once
/// \file The one binary container every anv1 file uses (genome files, checkpoints, strategy states):
///
///   offset 0   8 bytes   magic, names the kind ("ANV1GENO", "ANV1CKPT", "ANV1STAT")
///          8   u32       format version of that kind
///         12   u64       payload size in bytes
///         20   payload
///   20 + size  u64       FNV-1a 64 of every byte before it (header and payload)
///
/// All integers little-endian. The layout of each kind's payload is in docs/file_formats.md.

#include <cstdint>
#include <filesystem>
#include <string>

#include "anv1/core/binary.hpp"
#include "anv1/core/files.hpp"

namespace anv1 {

/// One kind of container file: its magic, the format version this build writes and reads, and the
/// name error messages use ("genome file").
struct ContainerKind {
  const char* magic;  ///< exactly 8 characters
  std::uint32_t version;
  const char* name;
  std::uint32_t oldest_readable = 0;  ///< oldest version still read (0: only `version`)
};

/// Size of the header (magic, version, payload size) and of the trailing checksum.
inline constexpr std::size_t kContainerHeaderBytes = 20;
inline constexpr std::size_t kContainerChecksumBytes = 8;

/// The file bytes of a container of `kind` holding `payload`.
inline std::string encode_container(const ContainerKind& kind, const std::string& payload) {
  BinaryWriter w;
  for (int i = 0; i < 8; ++i) w.u8(static_cast<std::uint8_t>(kind.magic[i]));
  w.u32(kind.version);
  w.u64(payload.size());
  std::string bytes = w.bytes() + payload;
  BinaryWriter sum;
  sum.u64(fnv1a64(bytes.data(), bytes.size()));
  return bytes + sum.bytes();
}

/// Whether `bytes` start with the magic of `kind` (a cheap test of which kind a file is).
inline bool has_container_magic(const ContainerKind& kind, const std::string& bytes) {
  return bytes.size() >= 8 && bytes.compare(0, 8, kind.magic, 8) == 0;
}

/// The payload of a container of `kind`. Throws FormatError starting with `what` (e.g. "genome file
/// 'x.genome'") when the bytes are of another kind, of another format version (the message names
/// both versions), truncated, padded or corrupted. Checks run in that order, so a file of an older
/// version is reported as such, not as corrupted.
/// A kind with `oldest_readable` also accepts the versions from it to `version`; `version_read`, when
/// given, receives the file's version.
inline std::string decode_container(const ContainerKind& kind, const std::string& bytes, const std::string& what,
                                    std::uint32_t* version_read = nullptr) {
  if (!has_container_magic(kind, bytes)) throw FormatError(what + ": not an anv1 " + kind.name);
  if (bytes.size() < kContainerHeaderBytes + kContainerChecksumBytes)
    throw FormatError(what + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  BinaryReader head(bytes.substr(8, 12), what);
  const std::uint32_t version = head.u32();
  const std::uint32_t oldest = kind.oldest_readable == 0 ? kind.version : kind.oldest_readable;
  if (version < oldest || version > kind.version)
    throw FormatError(what + ": format version " + std::to_string(version) + ", this build of anv1 reads version " +
                      (oldest == kind.version ? "" : std::to_string(oldest) + " to ") + std::to_string(kind.version) +
                      " (see docs/file_formats.md)");
  if (version_read) *version_read = version;
  const std::uint64_t size = head.u64();
  const std::uint64_t expected = kContainerHeaderBytes + kContainerChecksumBytes;
  if (size != bytes.size() - expected)
    throw FormatError(what + ": header says " + std::to_string(size) + " payload bytes, the file holds " +
                      std::to_string(bytes.size() - expected) + " (truncated or padded)");
  const std::size_t body = bytes.size() - kContainerChecksumBytes;
  BinaryReader tail(bytes.substr(body), what);
  if (tail.u64() != fnv1a64(bytes.data(), body)) throw FormatError(what + ": checksum mismatch (corrupted)");
  return bytes.substr(kContainerHeaderBytes, static_cast<std::size_t>(size));
}

/// Writes a container atomically (see atomic_write_file).
inline void write_container_file(const std::filesystem::path& path, const ContainerKind& kind,
                                 const std::string& payload) {
  atomic_write_file(path, encode_container(kind, payload));
}

/// Reads a container file's payload. Throws FormatError naming the file for anything that is not a
/// readable, intact container of `kind` (a missing file, a folder, a FIFO included).
/// `version_read` as for decode_container.
inline std::string read_container_file(const std::filesystem::path& path, const ContainerKind& kind,
                                       std::uint32_t* version_read = nullptr) {
  const std::string what = std::string(kind.name) + " '" + path.string() + "'";
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const FileError& e) {
    throw FormatError(what + ": " + e.reason());
  }
  return decode_container(kind, bytes, what, version_read);
}

}  // namespace anv1
