#include "coordinator/checkpoint_file.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <sstream>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "algorithms/hash.hpp"

namespace evo::coordinator {

namespace {

constexpr char kMagic[8] = {'E', 'V', 'O', 'C', 'K', 'P', 'T', '\n'};

std::array<std::uint32_t, 256> crc32c_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;  // reflected
    table[i] = c;
  }
  return table;
}

void put32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint64_t get(std::string_view bytes, std::size_t offset, int size) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[offset + i])) << (8 * i);
  }
  return v;
}

std::string hex(std::uint64_t v, int digits) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%0*llx", digits, static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::uint32_t crc32c(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = crc32c_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char byte : bytes) c = table[(c ^ static_cast<unsigned char>(byte)) & 0xffu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint64_t checkpoint_job_hash(const proto::JobSpec& spec) {
  proto::JobSpec copy = spec;
  copy.mutable_budget()->clear_evaluations();
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    copy.SerializeToCodedStream(&coded);
  }
  return algorithms::fnv1a(bytes);
}

std::string encode_checkpoint(const proto::Checkpoint& checkpoint) {
  std::string body;
  if (!checkpoint.SerializeToString(&body)) throw std::runtime_error("checkpoint: cannot serialise");
  std::string out(kMagic, sizeof kMagic);
  put32(out, kCheckpointFormatVersion);
  put32(out, crc32c(body));
  put64(out, body.size());
  put64(out, checkpoint_job_hash(checkpoint.spec()));
  put32(out, crc32c(out));
  out += body;
  return out;
}

proto::Checkpoint decode_checkpoint(std::string_view bytes, const std::string& file) {
  auto refuse = [&](const std::string& why) -> CorruptCheckpoint {
    return CorruptCheckpoint(file + ": " + why);
  };
  if (bytes.size() < kCheckpointHeaderBytes) {
    throw refuse("cut short: " + std::to_string(bytes.size()) + " bytes, less than the " +
                 std::to_string(kCheckpointHeaderBytes) + "-byte header");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw refuse("not an evo checkpoint (its first bytes are not the checkpoint header)");
  }
  const std::uint32_t header_crc = static_cast<std::uint32_t>(get(bytes, 32, 4));
  if (crc32c(bytes.substr(0, 32)) != header_crc) {
    throw refuse("header checksum mismatch (the header is damaged)");
  }
  const std::uint32_t version = static_cast<std::uint32_t>(get(bytes, 8, 4));
  if (version != kCheckpointFormatVersion) {
    throw refuse("format version " + std::to_string(version) + ", and this evo reads version " +
                 std::to_string(kCheckpointFormatVersion));
  }
  const std::uint64_t length = get(bytes, 16, 8);
  const std::uint64_t present = bytes.size() - kCheckpointHeaderBytes;
  if (length != present) {
    throw refuse(length > present ? "cut short: the body is " + std::to_string(present) + " of " +
                                        std::to_string(length) + " bytes"
                                  : "the body is " + std::to_string(present) +
                                        " bytes, longer than the " + std::to_string(length) +
                                        " the header gives");
  }
  const std::string_view body = bytes.substr(kCheckpointHeaderBytes);
  const std::uint32_t stored = static_cast<std::uint32_t>(get(bytes, 12, 4));
  const std::uint32_t computed = crc32c(body);
  if (stored != computed) {
    throw refuse("body checksum mismatch (CRC32C stored " + hex(stored, 8) + ", computed " +
                 hex(computed, 8) + "): the file is damaged");
  }
  proto::Checkpoint checkpoint;
  if (!checkpoint.ParseFromArray(body.data(), static_cast<int>(body.size())) || !checkpoint.has_spec()) {
    throw refuse("the body is not a Checkpoint message");
  }
  if (checkpoint_job_hash(checkpoint.spec()) != get(bytes, 24, 8)) {
    throw refuse("job hash mismatch (the body holds another job than the header names)");
  }
  return checkpoint;
}

std::optional<proto::Checkpoint> read_checkpoint_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in && !in.eof()) throw InvalidInput("cannot read " + file.string());
  return decode_checkpoint(buffer.str(), file.string());
}

std::optional<GoodCheckpoint> read_good_checkpoint(const std::filesystem::path& run_dir) {
  const std::filesystem::path newest = run_dir / kCheckpointFile;
  const std::filesystem::path previous = run_dir / kPreviousCheckpointFile;
  std::string refused;
  try {
    if (auto checkpoint = read_checkpoint_file(newest)) return GoodCheckpoint{std::move(*checkpoint), newest, ""};
    refused = newest.string() + " is missing";
  } catch (const CorruptCheckpoint& error) {
    refused = error.what();
  }
  try {
    if (auto checkpoint = read_checkpoint_file(previous)) {
      return GoodCheckpoint{std::move(*checkpoint), previous, refused};
    }
  } catch (const CorruptCheckpoint& error) {
    throw CorruptCheckpoint(refused + "; and the previous generation, " + error.what());
  }
  if (std::filesystem::exists(newest)) {
    throw CorruptCheckpoint(refused + "; and there is no previous generation (" +
                            previous.filename().string() + ") to fall back to");
  }
  return std::nullopt;
}

bool has_checkpoint(const std::filesystem::path& run_dir) {
  std::error_code ec;
  return std::filesystem::exists(run_dir / kCheckpointFile, ec) ||
         std::filesystem::exists(run_dir / kPreviousCheckpointFile, ec);
}

}  // namespace evo::coordinator
