kind: job
name: x
---
kind: job
