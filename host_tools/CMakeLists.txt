# The host tools: the YAML file reader, the companion computer's vision pipeline and node, the robot's Linux processes, the
# CAN bench tools and the plots.
add_subdirectory(config)
add_subdirectory(vision)
add_subdirectory(bench_nodes)
add_subdirectory(vision_node)
add_subdirectory(canbench)
add_subdirectory(plot)
