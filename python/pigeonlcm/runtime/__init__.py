"""The distributed real-time runtime seen from Python: the launcher that supervises one process per
vehicle, the plant and a logger (launcher, launch_options, processes), the LCM bus it watches (bus), the
configuration handed to the C++ executables (config), the flight log read back and the flight
summary written from it (flight_log, flight_summary), the machine's own stalls (machine_stalls)
and private network namespaces for multicast (netns)."""
