# The planner: its pure core (learn/, plan/: no I/O, no threads), the conversion layer to
# seek.v1 messages (convert/), and the gRPC server around them (server/).
add_subdirectory(learn)
add_subdirectory(plan)
add_subdirectory(convert)
add_subdirectory(server)
