/* the module's own source (never compiled: the case is only checked) */
