# Every child folder with a CMakeLists.txt is one part of components.
hitch_add_child_folders()
