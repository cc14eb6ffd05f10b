# hal: filled in by its issue
