hitch_add_child_folders()
