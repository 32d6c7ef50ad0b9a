# CMake generated Testfile for 
# Source directory: /work/main
# Build directory: /work/main/build
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
subdirs("proto")
subdirs("algorithms")
subdirs("transport")
subdirs("sim")
subdirs("coordinator")
subdirs("worker")
subdirs("cli")
subdirs("bench")
subdirs("tests")
