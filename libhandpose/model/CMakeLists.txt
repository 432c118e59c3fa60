handpose_add_module(NAME model
  SOURCES
    src/load_skinned_mesh.cc
    src/skeleton.cc
    src/skinned_mesh.cc
  PUBLIC_DEPS handpose::core OpenMeshCore
  PRIVATE_DEPS assimp::assimp)
