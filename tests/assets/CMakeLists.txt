# Data-driven checks of every robot under robots/: layout, URDF/MJCF agreement, simulation, tracking.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM_TEST REQUIRED IMPORTED_TARGET urdfdom)
gesture_add_test(assets robots LIBS gesture_sim mujoco::mujoco PkgConfig::URDFDOM_TEST)
