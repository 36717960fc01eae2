find_package(Catch2 2 REQUIRED)
include(Catch)
add_library(gaintune_catch_main OBJECT catch_main.cpp)
target_link_libraries(gaintune_catch_main PUBLIC Catch2::Catch2)
