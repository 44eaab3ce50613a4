# kumite_command_line: the parsing every program and the window share (kumite/command_line.h).
add_library(kumite_command_line STATIC command_line.cpp)
target_link_libraries(kumite_command_line PUBLIC kumite_sim Boost::program_options)
