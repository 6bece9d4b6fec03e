#include "octomap_validation.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace reflexplan::maps::detail {
namespace {

constexpr int kMaxDepth = 16;  // OctoMap's tree depth

struct Reader {
  std::string_view data;
  std::size_t pos;
  std::size_t nodes = 0;

  unsigned char byte() {
    if (pos >= data.size())
      throw std::runtime_error("node stream truncated at byte " + std::to_string(pos));
    return static_cast<unsigned char>(data[pos++]);
  }
  void skip(std::size_t n) {
    if (pos + n > data.size())
      throw std::runtime_error("node stream truncated at byte " + std::to_string(pos));
    pos += n;
  }
};

// .bt: each inner node writes two bytes with 2 bits per child (children 0-3, then 4-7):
// 00 unknown, 01 occupied leaf, 10 free leaf, 11 inner node (recursed into afterwards).
void walk_binary(Reader& r, int depth) {
  ++r.nodes;
  const unsigned char a = r.byte();
  const unsigned char b = r.byte();
  for (int i = 0; i < 8; ++i) {
    const unsigned bits = (i < 4 ? (a >> (2 * i)) : (b >> (2 * (i - 4)))) & 3u;
    if (bits == 3u) {
      if (depth + 1 >= kMaxDepth)
        throw std::runtime_error("node stream corrupt: inner node below the maximum depth at byte " +
                                 std::to_string(r.pos));
      walk_binary(r, depth + 1);
    } else if (bits != 0u) {
      ++r.nodes;
    }
  }
}

// .ot: each node writes a 4-byte float value and one byte of child-existence bits.
void walk_full(Reader& r, int depth) {
  ++r.nodes;
  const std::size_t value_at = r.pos;
  r.skip(4);
  float value = 0.0f;
  std::memcpy(&value, r.data.data() + value_at, 4);
  if (!std::isfinite(value))
    throw std::runtime_error("node stream corrupt: non-finite node value at byte " +
                             std::to_string(value_at));
  const unsigned char children = r.byte();
  for (int i = 0; i < 8; ++i) {
    if (children & (1u << i)) {
      if (depth + 1 > kMaxDepth)
        throw std::runtime_error("node stream corrupt: deeper than 16 levels at byte " +
                                 std::to_string(r.pos));
      walk_full(r, depth + 1);
    }
  }
}

}  // namespace

OctomapHeader parse_header(std::string_view content, bool binary) {
  if (content.empty()) throw std::runtime_error("file is empty");
  const std::string expected =
      binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  std::size_t pos = 0;
  const auto next_line = [&]() -> std::string {
    if (pos >= content.size()) throw std::runtime_error("header ends before 'data'");
    const std::size_t end = content.find('\n', pos);
    if (end == std::string_view::npos) throw std::runtime_error("header ends before 'data'");
    std::string line(content.substr(pos, end - pos));
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  };
  const std::string first = next_line();
  if (first.compare(0, expected.size(), expected) != 0)
    throw std::runtime_error("first line is not '" + expected + "' (wrong format or extension)");
  OctomapHeader h;
  bool have_res = false;
  for (int guard = 0; guard < 64; ++guard) {
    const std::string line = next_line();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "id") {
      in >> h.id;
    } else if (key == "size") {
      long long n = -1;
      in >> n;
      if (!in || n < 0) throw std::runtime_error("header key 'size' is not a count: '" + line + "'");
      h.size = static_cast<std::size_t>(n);
    } else if (key == "res") {
      in >> h.resolution;
      if (!in || !std::isfinite(h.resolution) || h.resolution <= 0.0)
        throw std::runtime_error("header key 'res' must be a positive number: '" + line + "'");
      have_res = true;
    } else if (key == "data") {
      h.data_offset = pos;
      if (!have_res) throw std::runtime_error("header has no 'res' key");
      if (!binary && h.id.empty()) throw std::runtime_error("header has no 'id' key");
      return h;
    } else {
      throw std::runtime_error("unknown header key '" + key + "'");
    }
  }
  throw std::runtime_error("header too long or has no 'data' line");
}

void validate_node_stream(std::string_view content, const OctomapHeader& header, bool binary) {
  Reader r{content, header.data_offset};
  if (header.size == 0) return;  // empty tree: OctoMap reads nothing
  if (binary)
    walk_binary(r, 0);
  else
    walk_full(r, 0);
  if (!binary && r.nodes != header.size)
    throw std::runtime_error("node stream has " + std::to_string(r.nodes) +
                             " nodes but header 'size' says " + std::to_string(header.size));
}

}  // namespace reflexplan::maps::detail
