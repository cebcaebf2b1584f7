# Another project using the installed firas: cmake -S . -B B
# -DCMAKE_PREFIX_PATH=PREFIX (tests/install/test_install.sh).
cmake_minimum_required(VERSION 3.16)
project(firas_consumer C)
find_package(firas 0.1 REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE firas::lcmtypes firas::model)
