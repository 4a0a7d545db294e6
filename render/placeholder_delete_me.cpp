namespace washboard::render {}
