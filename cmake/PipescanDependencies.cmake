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
