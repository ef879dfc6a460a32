# Object-kind plugins (`objects: {name: {kind: ...}}`): one source file and one line each.
mrqp_add_plugin(object_box SOURCES box.cpp)
mrqp_add_plugin(object_bag SOURCES bag.cpp)
mrqp_add_plugin(object_door SOURCES door.cpp)
mrqp_add_plugin(object_table SOURCES table.cpp)
mrqp_add_plugin(object_urdf SOURCES urdf.cpp)
