namespace washboard::fit {}
