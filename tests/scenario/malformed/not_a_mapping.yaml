# malformed: the top level is a list -> line 2
- name: not-a-mapping
- sequence: []
