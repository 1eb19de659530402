# pipescan-view: the desktop app (Qt 6 Widgets) over the same pipeline and analysis as `report`.
# The app's classes are a library so the GUI tests drive the same code the executable runs.
find_package(Qt6 REQUIRED COMPONENTS Widgets)
file(GLOB view_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/views/*.cpp)
list(REMOVE_ITEM view_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The tuning panel's tooltips: each config key's header comment (option_docs.py).
set(option_docs ${CMAKE_CURRENT_BINARY_DIR}/generated/option_docs.inc)
file(GLOB_RECURSE option_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/include/*.h ${PROJECT_SOURCE_DIR}/io/include/*.h)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_custom_command(OUTPUT ${option_docs}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
                   COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/option_docs.py ${PROJECT_SOURCE_DIR}/docs/formats.md
                           ${option_docs} ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/io/include
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/option_docs.py ${PROJECT_SOURCE_DIR}/docs/formats.md ${option_headers})
add_library(pipescan_view_app STATIC ${view_sources} ${option_docs})
target_include_directories(pipescan_view_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_target_properties(pipescan_view_app PROPERTIES AUTOMOC ON)
target_include_directories(pipescan_view_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipescan_view_app PUBLIC pipescan::reports pipescan::viz pipescan_app_common Qt6::Widgets
                      PRIVATE pipescan_warnings)
# Qt Widgets, CLI11, Eigen and the options and result headers dominate every file's compile time:
# precompiled once.
target_precompile_headers(pipescan_view_app PRIVATE <QtWidgets> <CLI/CLI.hpp> <Eigen/Core>
                          <pipescan/pipeline/inspection_options.h> <pipescan/reports/inspection_result.h>)
add_executable(pipescan-view main.cpp)
target_link_libraries(pipescan-view PRIVATE pipescan_view_app pipescan_warnings)
