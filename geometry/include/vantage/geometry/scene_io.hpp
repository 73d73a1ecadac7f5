#pragma once
// Scene file (YAML) loading and validation; format in docs/scene-format.md.

#include <cstddef>
#include <string>

#include "vantage/geometry/scene.hpp"

namespace vantage::geometry {

// Loads and validates a scene. Throws InputError (`file:line: field: problem`)
// on the first problem found: unknown keys, wrong types, NaN/inf, negative steps,
// empty ROI, zero-length rails, FOV >= 180 deg, missing or degenerate meshes.
// Relative paths in the file are resolved against the file's folder.
Scene LoadScene(const std::string& path);

// Same, from text; `name_for_messages` stands in for the file name.
Scene ParseScene(const std::string& yaml_text, const std::string& name_for_messages,
                 const std::string& base_dir = ".");

// Triangle mesh from OBJ/PLY/OFF/STL (CGAL). Throws InputError when the file is
// missing, unreadable or degenerate (no triangles, zero-area only, NaN).
TriangleMesh LoadMesh(const std::string& path);

// Decimates `mesh` in place to at most `max_triangles` triangles (CGAL edge
// collapse, Lindstrom-Turk cost and placement) and returns the deviation: the
// largest distance from a vertex of the input to the decimated surface, in the
// mesh's units. Returns 0 and leaves the mesh as it is when it fits. Throws
// InputError (file `mesh.name`) when the mesh cannot be brought under the budget.
double DecimateMesh(TriangleMesh& mesh, size_t max_triangles);

}  // namespace vantage::geometry
