cmake_minimum_required(VERSION 3.25)
project(wirewave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(WIREWAVE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(WIREWAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WIREWAVE_NATIVE "Tune for this machine's CPU (-march=native): faster, not portable" OFF)

option(WIREWAVE_BUILD_VIZ "Build the visualisation library (plot, render: Cairo, libpng, OSMesa)" ON)
option(WIREWAVE_BUILD_APP "Build the application: report, studies and the wirewave executable (CLI11)" ON)
option(WIREWAVE_BUILD_TESTS "Build the tests and the examples (Catch2; needs the application)" ON)
if(WIREWAVE_BUILD_APP AND NOT WIREWAVE_BUILD_VIZ)
  message(FATAL_ERROR "WIREWAVE_BUILD_APP needs WIREWAVE_BUILD_VIZ")
endif()
if(WIREWAVE_BUILD_TESTS AND NOT WIREWAVE_BUILD_APP)
  message(FATAL_ERROR "WIREWAVE_BUILD_TESTS needs WIREWAVE_BUILD_APP")
endif()

# dependencies: Debian packages only (scripts/bootstrap.sh installs them); each library needs
# only its own (the core: Eigen and toml++)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
if(WIREWAVE_BUILD_VIZ)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(WIREWAVE_CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg)
  pkg_check_modules(WIREWAVE_PNG REQUIRED IMPORTED_TARGET libpng)
  # OSMesa alone provides the GL symbols: linking libGL too makes glGetString return NULL
  # (rendering-notes.md), so never OpenGL::GL
  pkg_check_modules(WIREWAVE_OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()
if(WIREWAVE_BUILD_APP)
  find_package(CLI11 REQUIRED)
endif()
if(WIREWAVE_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()

# warnings and sanitizers apply to every target of this project
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wfloat-conversion)
if(WIREWAVE_WERROR)
  add_compile_options(-Werror)
endif()
if(WIREWAVE_NATIVE)
  add_compile_options(-march=native)
endif()
if(WIREWAVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++'s <regex> (used by Catch2's
  # main) when sanitizers are on; the release build keeps the warning.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
  # line tables only (after the build type's -g, so it wins): a sanitizer report's stack names file
  # and line with them, and the debug information of every type and variable would double the
  # build's time on CI
  add_compile_options(-g1)
  # the hot loops without their AVX2 clones (src/model/wide_loops.h): the release tests run the
  # clone this CPU picks, the sanitizer tests the baseline, so CI covers both
  add_compile_definitions(WIREWAVE_BASELINE_LOOPS)
endif()

# version and commit are baked into the binary for run facts
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE WIREWAVE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT WIREWAVE_GIT_COMMIT)
  set(WIREWAVE_GIT_COMMIT "unknown")
endif()
configure_file(src/version.cpp.in ${PROJECT_BINARY_DIR}/generated/version.cpp @ONLY)

# the shipped criteria sets are compiled in (a library user needs no data folder for them);
# CMake configures again when one changes
file(GLOB ww_criteria_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/criteria/*.toml)
list(SORT ww_criteria_files)
set(WIREWAVE_CRITERIA_ENTRIES "")
foreach(f IN LISTS ww_criteria_files)
  get_filename_component(stem ${f} NAME_WE)
  file(READ ${f} text)
  if(text MATCHES "\\)ww_criteria\"")
    message(FATAL_ERROR "${f} holds the raw-string delimiter )ww_criteria\"")
  endif()
  string(APPEND WIREWAVE_CRITERIA_ENTRIES "      {\"${stem}\", R\"ww_criteria(${text})ww_criteria\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
configure_file(src/scene/criteria_sets.cpp.in ${PROJECT_BINARY_DIR}/generated/criteria_sets.cpp @ONLY)

include(GNUInstallDirs)

# the core library: scene, model, solve, record, metrics, CSV/JSON output (Eigen and toml++, both private)
add_library(wirewave_core
  ${PROJECT_BINARY_DIR}/generated/version.cpp
  ${PROJECT_BINARY_DIR}/generated/criteria_sets.cpp
  src/base/interrupt.cpp
  src/base/csv.cpp
  src/base/random.cpp
  src/model/irregularities.cpp
  src/scene/error.cpp
  src/scene/spec.cpp
  src/scene/parse.cpp
  src/scene/finish.cpp
  src/scene/validate.cpp
  src/scene/reference_doc.cpp
  src/scene/criteria.cpp
  src/scene/data_dir.cpp
  src/model/pantograph.cpp
  src/model/assembly.cpp
  src/model/statics.cpp
  src/model/fe_catenary.cpp
  src/model/fe_line.cpp
  src/model/sine_points.cpp
  src/model/string_modal.cpp
  src/model/model.cpp
  src/model/run_cost.cpp
  src/model/wave.cpp
  src/model/integrator.cpp
  src/model/stiffness_model.cpp
  src/model/string_modal_model.cpp
  src/model/fe_model.cpp
  src/record/recording.cpp
  src/solve/step.cpp
  src/solve/simulate.cpp
  src/metrics/filter.cpp
  src/metrics/metrics.cpp
  src/metrics/validation.cpp
  src/metrics/verdict.cpp
  src/metrics/evaluation.cpp
  src/io/output.cpp
  src/io/read_simulation.cpp
  src/io/output_folder.cpp
  src/io/measurement.cpp
)
add_library(wirewave::core ALIAS wirewave_core)
# the random draws (studies, irregularities) are the same on every machine only if no multiply-add
# is fused (which -march=native would allow): they stay plain IEEE arithmetic
set_source_files_properties(src/base/random.cpp src/model/irregularities.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# where an installed executable finds the bundled scenes, relative to its bin folder
file(RELATIVE_PATH wirewave_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/wirewave)
set_property(SOURCE src/scene/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             WIREWAVE_DATA_FROM_BIN="${wirewave_data_from_bin}")
# position-independent, so that another project can link it into a shared library or a module
set_target_properties(wirewave_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_compile_features(wirewave_core PUBLIC cxx_std_17)
target_include_directories(wirewave_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wirewave_core PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus)

# the visualisation library: figures (Cairo, PNG, SVG) and frames (OSMesa), video through ffmpeg
if(WIREWAVE_BUILD_VIZ)
  add_library(wirewave_viz
    src/plot/png.cpp
    src/plot/figure.cpp
    src/plot/cairo_render.cpp
    src/plot/figures.cpp
    src/plot/spectrum.cpp
    src/render/frames.cpp
    src/render/draw_list.cpp
    src/render/draw_list_3d.cpp
    src/render/gl_backend.cpp
    src/render/render_frames.cpp
    src/render/video.cpp
  )
  add_library(wirewave::viz ALIAS wirewave_viz)
  set_target_properties(wirewave_viz PROPERTIES EXPORT_NAME viz POSITION_INDEPENDENT_CODE ON)
  find_package(Threads REQUIRED)  # render_frames draws frames on several threads
  target_link_libraries(wirewave_viz PUBLIC wirewave_core PRIVATE Eigen3::Eigen PkgConfig::WIREWAVE_CAIRO PkgConfig::WIREWAVE_PNG
                                                                  PkgConfig::WIREWAVE_OSMESA Threads::Threads)
endif()

if(WIREWAVE_BUILD_APP)
  # the application's library: reports and studies (worker processes, ffmpeg)
  add_library(wirewave_app STATIC
    src/report/report.cpp
    src/report/compare_report.cpp
    src/report/report_animation.cpp
    src/study/study.cpp
    src/study/run_study.cpp
    src/study/study_report.cpp
  )
  target_link_libraries(wirewave_app PUBLIC wirewave_viz PRIVATE tomlplusplus::tomlplusplus)
  # a Monte Carlo study's draws are the same on every machine only if no multiply-add is fused
  # (which -march=native would allow): draw_value stays plain IEEE arithmetic
  set_source_files_properties(src/study/study.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

  # the executable: a thin CLI11 layer, one file per subcommand; it finds its bundled scenes
  # where it is (the build tree links them into share/wirewave, the install puts them there)
  add_executable(wirewave
    src/cli/main.cpp
    src/cli/common.cpp
    src/cli/cmd_check.cpp
    src/cli/cmd_simulate.cpp
    src/cli/cmd_bench.cpp
    src/cli/cmd_scene_reference.cpp
    src/cli/cmd_validate.cpp
    src/cli/cmd_plot.cpp
    src/cli/cmd_report.cpp
    src/cli/cmd_sweep.cpp
    src/cli/cmd_render.cpp
    src/cli/cmd_pantographs.cpp
    src/cli/cmd_pantograph_frf.cpp
    src/cli/cmd_compare.cpp
  )
  target_link_libraries(wirewave PRIVATE wirewave_app CLI11::CLI11)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/wirewave)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scenes ${PROJECT_BINARY_DIR}/share/wirewave/scenes SYMBOLIC)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/pantographs ${PROJECT_BINARY_DIR}/share/wirewave/pantographs SYMBOLIC)
  install(TARGETS wirewave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# install: headers, libraries, bundled scenes and a CMake package (find_package(wirewave),
# wirewave::core and wirewave::viz)
include(CMakePackageConfigHelpers)
# one export set per library: a project that uses only the core needs only Eigen and toml++
install(TARGETS wirewave_core EXPORT wirewaveCoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT wirewaveCoreTargets NAMESPACE wirewave:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wirewave)
if(WIREWAVE_BUILD_VIZ)
  install(TARGETS wirewave_viz EXPORT wirewaveVizTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT wirewaveVizTargets NAMESPACE wirewave:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wirewave)
endif()
# the headers of the installed libraries (report.h and study.h belong to the application, the
# catenary models' interface to the core's inside)
set(wirewave_not_installed PATTERN report.h EXCLUDE PATTERN study.h EXCLUDE PATTERN catenary_model.h EXCLUDE)
if(NOT WIREWAVE_BUILD_VIZ)
  list(APPEND wirewave_not_installed PATTERN figure.h EXCLUDE PATTERN plots.h EXCLUDE PATTERN png.h EXCLUDE
       PATTERN render.h EXCLUDE)
endif()
install(DIRECTORY include/wirewave DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${wirewave_not_installed})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wirewave/scenes)
install(DIRECTORY pantographs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wirewave/pantographs)
install(DIRECTORY criteria/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wirewave/criteria)
configure_package_config_file(cmake/wirewaveConfig.cmake.in ${PROJECT_BINARY_DIR}/wirewaveConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wirewave)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wirewaveConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wirewaveConfig.cmake ${PROJECT_BINARY_DIR}/wirewaveConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wirewave)

if(NOT WIREWAVE_BUILD_TESTS)
  return()
endif()

# tests: one Catch2 binary registered with CTest
enable_testing()
add_executable(wirewave_tests
  tests/main.cpp
  tests/helpers.cpp
  tests/image.cpp
  tests/unit/test_scene.cpp
  tests/unit/test_filter.cpp
  tests/unit/test_metrics.cpp
  tests/unit/test_verdict.cpp
  tests/unit/test_figure.cpp
  tests/unit/test_sine_points.cpp
  tests/physics/test_pantograph.cpp
  tests/physics/test_integrators.cpp
  tests/physics/test_pantograph_nonlinear.cpp
  tests/physics/test_two_strips.cpp
  tests/physics/test_spans.cpp
  tests/physics/test_moving_window.cpp
  tests/physics/test_overlaps.cpp
  tests/physics/test_statics.cpp
  tests/physics/test_stiffness_model.cpp
  tests/physics/test_fe.cpp
  tests/physics/test_irregularities.cpp
  tests/physics/test_as_built.cpp
  tests/unit/test_pantograph_library.cpp
  tests/physics/test_string_modal.cpp
  tests/physics/test_wire_field.cpp
  tests/physics/test_step.cpp
  tests/unit/test_finish_scene.cpp
  tests/cli/test_cli.cpp
  tests/cli/test_browser.cpp
  tests/cli/test_sweep.cpp
  tests/cli/test_compare.cpp
  tests/cli/test_output_folder.cpp
  tests/cli/test_refusals.cpp
  tests/cli/test_fuzz.cpp
  tests/cli/test_readback.cpp
  tests/cli/test_new_user.cpp
  tests/render/test_render.cpp
)
target_include_directories(wirewave_tests PRIVATE src)
target_link_libraries(wirewave_tests PRIVATE wirewave_app Catch2::Catch2 Eigen3::Eigen PkgConfig::WIREWAVE_CAIRO)
target_compile_definitions(wirewave_tests PRIVATE
  WIREWAVE_EXE="$<TARGET_FILE:wirewave>"
  WIREWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WIREWAVE_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")
add_dependencies(wirewave_tests wirewave)
# two tiers: `ctest -L fast` for the edit-compile-test loop (under a minute), `-L slow` for the
# browser, every shipped scene, sweeps, the fuzzer, videos (Catch2 tag [slow]); plain ctest runs both
include(Catch)
catch_discover_tests(wirewave_tests TEST_SPEC "~[slow]" PROPERTIES LABELS fast)
catch_discover_tests(wirewave_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow)

# the examples: small programs on the public headers only, built here and run as tests (CI also
# builds them alone against an installed package)
add_subdirectory(examples)
