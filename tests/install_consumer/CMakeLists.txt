# A separate project that uses an installed HapticTwin, as a user's would (see tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.20)
project(HapticTwinConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(HapticTwin REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE HapticTwin::haptictwin)
target_compile_definitions(consumer PRIVATE MODELS_DIR="${HapticTwin_MODELS_DIR}")
