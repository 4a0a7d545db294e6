namespace washboard::sim {}
