# the file holds only comments: there is no document
# expect: E002 at 1:1
# (nothing but comments)
