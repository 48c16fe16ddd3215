add_subdirectory(io)
add_subdirectory(video)
add_subdirectory(link)
add_subdirectory(geometry)
