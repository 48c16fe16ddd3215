# SPDX-License-Identifier: Apache-2.0
add_subdirectory(scene)
add_subdirectory(robot)
add_subdirectory(eval)
add_subdirectory(board)
add_subdirectory(camera)
add_subdirectory(cli)
add_subdirectory(cosim)
add_subdirectory(nav)
