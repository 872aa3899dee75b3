# Option handling shared by every app.
add_library(haptictwin_app_common STATIC common/app_options.cpp)
target_include_directories(haptictwin_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(haptictwin_app_common PUBLIC haptictwin Boost::program_options)
target_compile_options(haptictwin_app_common PRIVATE ${HAPTICTWIN_WARNINGS})

add_executable(haptictwin-run haptictwin-run/main.cpp)
target_link_libraries(haptictwin-run PRIVATE haptictwin_app_common haptictwin_alloc_counter)
target_compile_options(haptictwin-run PRIVATE ${HAPTICTWIN_WARNINGS})

install(TARGETS haptictwin-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
