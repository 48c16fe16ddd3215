# SPDX-License-Identifier: Apache-2.0
# The host's side of the serial parameter link: the client, and byte streams (a serial device;
# the simulated board in sim/board is another).
add_library(stereowalk_link STATIC src/link_client.cpp src/serial_port.cpp)
target_include_directories(stereowalk_link PUBLIC include)
target_link_libraries(stereowalk_link PUBLIC stereowalk_error stereowalk_link_protocol PRIVATE stereowalk_warnings)
