# (filled in as the folder's library is written)
