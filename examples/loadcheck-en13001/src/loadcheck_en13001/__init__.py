"""EN 13001-2:2014 for loadcheck: the worked example of a third-party plugin.

The plugin module is `loadcheck_en13001.plugin`; its data file `en13001-2_2014.toml`
ships beside it. See ../../docs/plugin-authors.md in the loadcheck repository.
"""
