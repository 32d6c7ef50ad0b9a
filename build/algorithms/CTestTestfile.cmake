# CMake generated Testfile for 
# Source directory: /work/main/algorithms
# Build directory: /work/main/build/algorithms
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
