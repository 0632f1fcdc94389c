#pragma once
// Exports of a skeleton (DESIGN.md §3): the graph as PLY (element vertex x y z, element edge
// vertex1 vertex2; ASCII), raw uint8 grids (VOID.raw: 1 = void; COMPLEX.raw: the Khalimsky
// grid, 1 = face present), the "skeleton" object of the stats JSON. Files are written to a
// temporary file in the same directory and renamed into place.
#include <cstdint>
#include <span>
#include <string>

#include "skeleton/graph.h"

namespace vkskel::skeleton {

struct Result;

struct ImportancePoints;

// The graph as PLY: vertices x y z (world space) and edges vertex1 vertex2; with importance
// points, each vertex also carries, per light l, its importance point as properties ix iy iz
// (light 0) and ix<l> iy<l> iz<l> (light l > 0); nan where the light has none.
std::string ply_text(const SkeletonGraph& graph, const ImportancePoints* importance = nullptr);
// The stats JSON "skeleton" object (no trailing newline).
std::string stats_json_object(const Result& result);

// Writes bytes to path atomically; throws SkeletonError naming the path on failure.
void write_file_atomically(const std::string& path, std::span<const uint8_t> bytes);
void write_file_atomically(const std::string& path, const std::string& text);

void write_ply(const std::string& path, const SkeletonGraph& graph);
void write_void_raw(const std::string& path, const Result& result);
void write_complex_raw(const std::string& path, const Result& result);

}  // namespace vkskel::skeleton
