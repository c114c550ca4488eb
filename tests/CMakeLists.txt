add_subdirectory(core)
add_subdirectory(sim_world)
add_subdirectory(comm)
add_subdirectory(integration)
