/* outside the module's folder m/ */
