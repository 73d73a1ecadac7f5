v 1
---
,ersio