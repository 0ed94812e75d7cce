# Every child folder with a CMakeLists.txt is one part of hil.
hitch_add_child_folders()
