add_subdirectory(server)
add_subdirectory(web)
add_subdirectory(cli)
