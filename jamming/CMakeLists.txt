# jamming/: GSL fits; library rc_jamming lands with its issue.
