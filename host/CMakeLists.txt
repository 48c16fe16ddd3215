add_subdirectory(io)
add_subdirectory(video)
add_subdirectory(link)
