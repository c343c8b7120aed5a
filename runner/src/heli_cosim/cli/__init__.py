"""The console scripts: one module per command (cosim, compare, campaign, trim,
linearize), sharing the error ending and the logging set-up of `common`."""
