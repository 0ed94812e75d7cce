# Every child folder with a CMakeLists.txt is one part of supervisor.
hitch_add_child_folders()
