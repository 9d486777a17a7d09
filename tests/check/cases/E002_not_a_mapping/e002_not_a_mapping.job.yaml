# the document is a list, not a mapping with a 'kind' key
# expect: E002 at 3:1
- kind: job
- name: e002_not_a_mapping
