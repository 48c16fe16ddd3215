add_subdirectory(scene)
add_subdirectory(eval)
add_subdirectory(cli)
add_subdirectory(cosim)
