# Every child folder with a CMakeLists.txt is one part of framework.
hitch_add_child_folders()
