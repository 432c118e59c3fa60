# The library, one folder a module, bottom up: a module uses only those listed before it.
add_subdirectory(core)
add_subdirectory(eval)
add_subdirectory(model)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(forest)
add_subdirectory(convnet)
