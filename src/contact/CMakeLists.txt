# Contact areas and their differences (paper §III-A). The difference matrix runs on core's parallel_for.
tipforge_add_module(contact DEPS tipforge::core tipforge::geometry tipforge::io)
