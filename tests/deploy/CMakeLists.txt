# Deployment files (deploy/Dockerfile, compose.yaml, kubernetes/, systemd/): parsed and
# checked, then the commands they run are run outside a container on loopback.
add_test(NAME deploy.FilesParseAndTheirCommandsRunAJob
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy_files.py $<TARGET_FILE:evo>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deploy_check)
set_tests_properties(deploy.FilesParseAndTheirCommandsRunAJob PROPERTIES TIMEOUT 300)
# The image deploy/Dockerfile builds: its runtime stage's packages against what the installed
# runtime component links (cmake --install of this build folder), its user, the build
# context's .dockerignore, and its entrypoint run for real.
add_test(NAME deploy.ImageHoldsOnlyTheRuntimeAndItsEntrypointHoldsOnExit2
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy_image.py $<TARGET_FILE:evo>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/image_check)
set_tests_properties(deploy.ImageHoldsOnlyTheRuntimeAndItsEntrypointHoldsOnExit2 PROPERTIES TIMEOUT 300)
