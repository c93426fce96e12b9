# Contact areas and their differences (paper §III-A). The difference matrix uses std::thread.
tipforge_add_module(contact DEPS tipforge::core tipforge::geometry tipforge::io PRIVATE_DEPS Threads::Threads)
