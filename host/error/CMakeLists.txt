# SPDX-License-Identifier: Apache-2.0
# stereowalk::Error, the base of every error reported to the user (header only).
add_library(stereowalk_error INTERFACE)
target_include_directories(stereowalk_error INTERFACE include)
