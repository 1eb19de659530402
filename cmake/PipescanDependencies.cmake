# Every dependency is a Debian 12 package; scripts/setup.sh installs them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)       # libeigen3-dev
find_package(tl-expected REQUIRED)                # libexpected-dev
find_package(nlohmann_json 3.11 REQUIRED)         # nlohmann-json3-dev
find_package(CLI11 REQUIRED)                      # libcli11-dev
find_package(tomlplusplus 3 REQUIRED)            # libtomlplusplus-dev
if(PIPESCAN_TESTS)
  find_package(GTest REQUIRED)                    # libgtest-dev
  include(GoogleTest)
endif()
if(PIPESCAN_BENCH)
  find_package(benchmark REQUIRED)                # libbenchmark-dev
endif()
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui)  # qt6-base-dev: QPainter, QImage, QPdfWriter (headless)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc)  # libopencv-dev: colour maps, polar warps
# libpcl-dev: point clouds and PLY. VTK is not needed for PLY and its CMake config breaks in a
# project without MPI (../shared/research/build-notes.md, pitfall 3).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED QUIET COMPONENTS common io)
