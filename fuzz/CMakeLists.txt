# libFuzzer targets (HAPTICTWIN_FUZZ=ON, clang): every source of the build is already compiled
# with ASan + UBSan and -fsanitize=fuzzer-no-link (top-level CMakeLists.txt); the targets link
# libFuzzer's main. tools/sanitize-and-fuzz.sh runs them with their corpora (docs/testing.md).
add_library(haptictwin_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(haptictwin_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(haptictwin_fuzz_support PRIVATE ${HAPTICTWIN_WARNINGS})

set(HAPTICTWIN_FUZZ_TARGETS fuzz_urdf fuzz_timed_csv fuzz_protocol)
if(HAPTICTWIN_BUILD_APPS)
  list(APPEND HAPTICTWIN_FUZZ_TARGETS fuzz_manifest)
endif()
foreach(name IN LISTS HAPTICTWIN_FUZZ_TARGETS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE haptictwin haptictwin_fuzz_support)
  target_compile_options(${name} PRIVATE ${HAPTICTWIN_WARNINGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
if(HAPTICTWIN_BUILD_APPS)
  target_link_libraries(fuzz_manifest PRIVATE haptictwin_app_common)
endif()

# Writes the protocol target's seed datagrams with the library's encode().
add_executable(haptictwin-fuzz-protocol-seeds protocol_seeds.cpp)
target_link_libraries(haptictwin-fuzz-protocol-seeds PRIVATE haptictwin)
target_compile_options(haptictwin-fuzz-protocol-seeds PRIVATE ${HAPTICTWIN_WARNINGS})

add_custom_target(haptictwin-fuzz DEPENDS ${HAPTICTWIN_FUZZ_TARGETS} haptictwin-fuzz-protocol-seeds)
