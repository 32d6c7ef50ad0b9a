# Deployment files (deploy/Dockerfile, compose.yaml, kubernetes/, systemd/): parsed and
# checked, then the commands they run are run outside a container on loopback.
add_test(NAME deploy.FilesParseAndTheirCommandsRunAJob
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy_files.py $<TARGET_FILE:evo>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deploy_check)
set_tests_properties(deploy.FilesParseAndTheirCommandsRunAJob PROPERTIES TIMEOUT 300)
