"""The operations of `pigeon-swarm log` over LCM event logs, one module per subcommand (info, show,
plot, export, replay, check) over the shared event reading (events). A log's info here is not the
flight summary a launch writes (runtime/flight_summary.py)."""
