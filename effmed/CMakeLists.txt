# effmed/: effective-medium models (CVODE); library rc_effmed lands with its issue.
