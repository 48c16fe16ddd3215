# SPDX-License-Identifier: Apache-2.0
# The floor by randomized Hough transform, the classification of 3D points, the filters of
# wrong disparities (speckles, edge bands of foreground fattening) and the registration of two
# views (Eigen only).
add_library(stereowalk_perception STATIC src/floor.cpp src/edge_filter.cpp
            src/speckle_filter.cpp src/view_registration.cpp)
target_include_directories(stereowalk_perception PUBLIC include)
target_link_libraries(stereowalk_perception PUBLIC stereowalk_geometry Eigen3::Eigen
                      PRIVATE stereowalk_warnings)
