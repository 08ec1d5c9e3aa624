# The installed package, tested as a user would use it (tests/install/install_test.cmake). Not in
# the sanitizer build: a consumer of instrumented libraries would need the sanitizer flags itself.
if(NOT THRUSTSPACE_SANITIZE)
  add_test(NAME install.consumer_project
    COMMAND "${CMAKE_COMMAND}" -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
            -DLAYOUT=${PROJECT_SOURCE_DIR}/layouts/ghobadi2020-config3.json
            "-DGENERATOR=${CMAKE_GENERATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install.consumer_project PROPERTIES LABELS "install" TIMEOUT 600 COST 150)
endif()
