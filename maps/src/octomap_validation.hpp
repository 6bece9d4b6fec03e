#pragma once
// Structural validation of OctoMap file payloads, so corrupt files give an error instead of
// driving OctoMap's recursive readers into garbage.
#include <cstddef>
#include <string>
#include <string_view>

namespace reflexplan::maps::detail {

struct OctomapHeader {
  std::string id;           // tree type, e.g. "OcTree"
  double resolution = 0.0;  // m
  std::size_t size = 0;     // node count claimed by the header
  std::size_t data_offset = 0;  // byte offset of the node stream
};

// Parses the text header of `.bt` (binary == true) or `.ot` content. Throws std::runtime_error
// with a description (without the file name) on any problem.
OctomapHeader parse_header(std::string_view content, bool binary);

// Walks the node stream starting at header.data_offset and checks that it is well formed
// (child codes valid, depth <= 16, stream not truncated). Throws std::runtime_error otherwise.
void validate_node_stream(std::string_view content, const OctomapHeader& header, bool binary);

}  // namespace reflexplan::maps::detail
