# The host tools: the companion computer's vision node, the robot's Linux processes, the CAN bench tools and
# the plots.
add_subdirectory(vision)
add_subdirectory(bench_nodes)
add_subdirectory(canbench)
add_subdirectory(plot)
