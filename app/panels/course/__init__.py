"""The Lessons tab and the lecture presets: what a teacher shows and a student works through."""
