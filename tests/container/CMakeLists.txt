# The container image (Containerfile, docs/image.md) built as an mmdebstrap root filesystem and a batch shard run
# in it as the image's user. Needs root, mmdebstrap and the Debian mirror; ~25 min on 2 loaded cores (a full build
# of the program inside the root filesystem). Labels `container` and `slow`: not in setup.sh's default run;
# `ctest --test-dir build -L container` runs it. The downloaded .debs stay in build/container/apt-cache.
add_test(NAME container.rootfs
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/build_rootfs.sh" "${GESTURE_SOURCE_ROOT}" "${CMAKE_BINARY_DIR}/container")
set_tests_properties(container.rootfs PROPERTIES LABELS "container;slow" SKIP_RETURN_CODE 77 TIMEOUT 5400)
