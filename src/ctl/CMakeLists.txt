# ctl: the reference controller. owt_ctl holds the control laws (bus-independent, RT-safe)
# and the controller's side of the CAN matrix; owt-ctl is the separate program that closes
# the loop over the bus.
owt_library(ctl SOURCES ctl.c ctl_link.c ctl_loop.c LIBS owt_can owt_bus owt_core)
add_executable(owt-ctl owt_ctl_main.c ecu_args.c ecu_bus.c)
target_link_libraries(owt-ctl PRIVATE owt_ctl owt_runtime owt_can owt_bus owt_core ${MATH_LIB})
set_target_properties(owt-ctl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Bladed-interface (DISCON) host: the avrSWAP binding shared by `owt-hil sim --discon`
# and owt-discon (owt/discon.h).
add_library(owt_discon STATIC discon.c discon_link.c)
target_include_directories(owt_discon PUBLIC ${OWT_SOURCE_DIR}/include)
target_link_libraries(owt_discon PUBLIC owt_ctl owt_can owt_core ${CMAKE_DL_LIBS} ${MATH_LIB})
# owt-discon: a DISCON library as a virtual controller ECU on CAN (docs/controllers.md)
add_executable(owt-discon owt_discon_main.c ecu_args.c ecu_bus.c)
target_link_libraries(owt-discon PRIVATE owt_discon owt_runtime owt_can owt_bus owt_core ${MATH_LIB})
set_target_properties(owt-discon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
