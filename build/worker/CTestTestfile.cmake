# CMake generated Testfile for 
# Source directory: /work/main/worker
# Build directory: /work/main/build/worker
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
