find_package(benchmark REQUIRED)
# Every bench/*.cpp is one Google Benchmark executable named bench_<file>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${bench_sources})
  get_filename_component(stem ${source} NAME_WE)
  add_executable(bench_${stem} ${source})
  target_link_libraries(bench_${stem} PRIVATE cmpcc_core cmpcc_io cmpcc_sim cmpcc_scenario cmpcc_run benchmark::benchmark
    benchmark::benchmark_main)
endforeach()
