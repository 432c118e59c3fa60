// The structure of a glTF 2.0 file (.gltf, or the JSON chunk of a .glb), checked before assimp reads
// it: assimp's glTF importer dereferences what it does not check, and a missing required field or an
// index past its array (an accessor without componentType, a skin's joint that is no node) crashes it.
// This checks what the glTF 2.0 specification requires of the objects a skinned mesh uses: required
// fields, every index within its array, accessors within their buffer views and buffer views within
// their buffers; beyond the specification, a skin's inverse bind matrices (one a joint) and attributes
// of one count a primitive, which the importer assumes. Files of other formats pass through unchecked.
#pragma once

#include <filesystem>

namespace handpose {

// Throws Error naming the file and the object (e.g. "accessors[3]") at the first violation.
void CheckGltfStructure(const std::filesystem::path& path);

}  // namespace handpose
